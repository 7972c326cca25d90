; Pick and Place: move the apple from the tray onto the plate.
(define (problem pick_and_place)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    apple - food
    tray plate - location
  )
  (:init
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (At apple tray)
    (isNotFree tray)
  )
  (:goal (and
    (At apple plate)
  ))
)
