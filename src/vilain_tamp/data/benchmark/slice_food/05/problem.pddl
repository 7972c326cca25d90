(define (problem slice_food_05)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    cucumber - food
    knife - tool
  )
  (:init
    (At cucumber cutting_board)
    (At knife knife_holder)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree cutting_board)
    (isNotFree knife_holder)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (isSliced cucumber)
  ))
)
