(define (problem pick_obstacle_dual_05)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    lemon apple - food
    knife - tool
  )
  (:init
    (At apple plate)
    (At knife knife_holder)
    (At lemon tray)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach a_bot lemon plate2)
    (CanNotReach b_bot lemon plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At lemon plate)
  ))
)
