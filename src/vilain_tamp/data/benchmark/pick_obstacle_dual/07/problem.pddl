(define (problem pick_obstacle_dual_07)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    apple tomato - food
    knife - tool
  )
  (:init
    (At apple tray)
    (At knife knife_holder)
    (At tomato bowl)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach a_bot tomato plate2)
    (CanNotReach b_bot tomato plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree bowl)
    (isNotFree knife_holder)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At apple bowl)
  ))
)
