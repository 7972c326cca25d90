(define (problem pick_obstacle_dual_03)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    tomato potato - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At potato plate2)
    (At tomato tray)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate2)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At tomato plate2)
  ))
)
