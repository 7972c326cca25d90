(define (problem pick_obstacle_single_08)
  (:domain cooking)
  (:objects
    a_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    orange banana - food
    knife - tool
  )
  (:init
    (At banana plate)
    (At knife knife_holder)
    (At orange tray)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (isNotFree knife_holder)
    (isNotFree plate)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At orange plate)
  ))
)
