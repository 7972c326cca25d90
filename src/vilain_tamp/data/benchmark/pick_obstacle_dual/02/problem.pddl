(define (problem pick_obstacle_dual_02)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    orange lemon - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At lemon bowl)
    (At orange tray)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree bowl)
    (isNotFree knife_holder)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At orange bowl)
  ))
)
