(define (problem pick_obstacle_single_06)
  (:domain cooking)
  (:objects
    b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    potato orange - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At orange plate2)
    (At potato tray)
    (CanNotReach b_bot potato plate)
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
