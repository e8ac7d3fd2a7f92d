<library path="lib/libssg_perception_nodelet">
  <class name="ssg_perception/PerceptionNodelet" type="ssg_perception::PerceptionNodelet" base_class_type="nodelet::Nodelet">
    <description>The perception node (perception_node.h) as a nodelet.</description>
  </class>
</library>
