(define (problem slice_and_serve_11)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    orange - food
    knife - tool
  )
  (:init
    (At knife knife_holder)
    (At orange tray)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (isSliced orange)
    (Served orange bowl)
  ))
)
