(define (problem pick_and_place_05)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    potato - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At potato tray)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach a_bot potato plate2)
    (CanNotReach b_bot potato plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At potato plate)
  ))
)
