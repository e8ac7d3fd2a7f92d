(define (problem fixture)
  (:domain ssg_manipulation)
  (:objects
    fixed_arm rover_arm - arm
    fixed_base rover_by_bin rover_start - basepose
    box cup - item
    at_box at_cup bin shelf - location
    fixed rover - robot
  )
  (:init
    (base_at fixed_base)
    (base_at rover_start)
    (can_handover fixed_arm fixed_base rover_arm rover_start)
    (can_handover rover_arm rover_start fixed_arm fixed_base)
    (free fixed_arm)
    (free rover_arm)
    (in box at_box)
    (in cup at_cup)
    (mobile rover)
    (pose_of fixed_base fixed)
    (pose_of rover_by_bin rover)
    (pose_of rover_start rover)
    (reaches fixed_arm at_box fixed_base)
    (reaches fixed_arm at_cup fixed_base)
    (reaches fixed_arm shelf fixed_base)
    (reaches rover_arm bin rover_by_bin)
  )
  (:goal (and
    (in box bin)
    (in cup bin)
  ))
)
