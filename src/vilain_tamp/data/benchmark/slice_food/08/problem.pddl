(define (problem slice_food_08)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    eggplant - food
    knife - tool
  )
  (:init
    (At eggplant plate2)
    (At knife knife_holder)
    (CanNotReach a_bot eggplant bowl)
    (CanNotReach a_bot eggplant plate2)
    (CanNotReach a_bot knife knife_holder)
    (CanNotReach b_bot eggplant bowl)
    (CanNotReach b_bot eggplant plate)
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (isNotFree knife_holder)
    (isNotFree plate2)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (isSliced eggplant)
  ))
)
