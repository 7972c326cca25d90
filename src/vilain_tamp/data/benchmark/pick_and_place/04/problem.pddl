(define (problem pick_and_place_04)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    lemon - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At lemon tray)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At lemon cutting_board)
  ))
)
