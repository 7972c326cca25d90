(define (problem pick_obstacle_single_07)
  (:domain cooking)
  (:objects
    a_bot - robot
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
    (HandEmpty a_bot)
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
