; Slice and Serve: slice the cucumber that lies on the tray and serve it in the bowl.
; a_bot cannot reach the knife in its holder, so b_bot must slice and a_bot must fixture.
(define (problem slice_and_serve)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    knife - tool
    cucumber - food
    tray cutting_board knife_holder bowl plate - location
  )
  (:init
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (At cucumber tray)
    (isNotFree tray)
    (At knife knife_holder)
    (isNotFree knife_holder)
    (ToolHolder knife_holder)
    (isWorkspace cutting_board)
    (CanNotReach a_bot knife knife_holder)
  )
  (:goal (and
    (isSliced cucumber)
    (Served cucumber bowl)
  ))
)
