(define (problem pick_and_place_10)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    tomato apple - food
    knife - tool
  )
  (:init
    (At apple tray)
    (At knife knife_holder)
    (At tomato plate2)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach a_bot tomato plate2)
    (CanNotReach b_bot tomato plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate2)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At tomato bowl)
  ))
)
