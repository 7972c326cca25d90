; Unsolvable: slice the cucumber, but neither arm can reach the knife in its holder.
(define (problem unsolvable)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    knife - tool
    cucumber - food
    tray cutting_board knife_holder - location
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
    (CanNotReach b_bot knife knife_holder)
  )
  (:goal (and
    (isSliced cucumber)
  ))
)
