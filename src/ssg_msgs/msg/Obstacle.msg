# An obstacle in the workspace, as a primitive shape.

string id                       # unique name of the obstacle
shape_msgs/SolidPrimitive shape # BOX (x, y, z full sizes), CYLINDER (height, radius) or SPHERE (radius) [m]
geometry_msgs/Pose pose         # pose of the shape's centre in header.frame_id of the array [m]
