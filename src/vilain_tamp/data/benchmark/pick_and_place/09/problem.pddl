(define (problem pick_and_place_09)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    cucumber - food
    knife - tool
  )
  (:init
    (At cucumber plate)
    (At knife knife_holder)
    (CanNotReach a_bot cucumber plate2)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach b_bot cucumber plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At cucumber tray)
  ))
)
