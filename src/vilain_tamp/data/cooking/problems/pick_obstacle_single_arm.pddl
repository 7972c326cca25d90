; Pick Obstacle Single Arm: as Pick Obstacle Dual Arm, but only b_bot may be used, so it must
; clear the plate first (only b_bot is an object of the problem).
(define (problem pick_obstacle_single_arm)
  (:domain cooking)
  (:objects
    b_bot - robot
    apple tomato - food
    tray plate plate2 - location
  )
  (:init
    (HandEmpty b_bot)
    (At apple tray)
    (isNotFree tray)
    (At tomato plate)
    (isNotFree plate)
  )
  (:goal (and
    (At apple plate)
  ))
)
