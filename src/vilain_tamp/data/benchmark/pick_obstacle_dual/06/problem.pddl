(define (problem pick_obstacle_dual_06)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    potato orange - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At orange plate2)
    (At potato tray)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach a_bot potato plate2)
    (CanNotReach b_bot potato plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate2)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At potato plate2)
  ))
)
