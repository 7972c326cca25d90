; Pick Obstacle Dual Arm: put the apple on the plate, where a tomato is in the way;
; one arm moves the tomato to plate2 (temporary storage), the other places the apple.
(define (problem pick_obstacle_dual_arm)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    apple tomato - food
    tray plate plate2 - location
  )
  (:init
    (HandEmpty a_bot)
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
