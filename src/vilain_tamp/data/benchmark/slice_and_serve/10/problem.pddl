(define (problem slice_and_serve_10)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    carrot apple - food
    knife - tool
  )
  (:init
    (At apple plate)
    (At carrot tray)
    (At knife knife_holder)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (isSliced carrot)
    (Served carrot bowl)
  ))
)
