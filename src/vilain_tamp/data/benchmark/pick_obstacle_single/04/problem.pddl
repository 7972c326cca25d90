(define (problem pick_obstacle_single_04)
  (:domain cooking)
  (:objects
    a_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    apple carrot - food
    knife - tool
  )
  (:init
    (At apple tray)
    (At carrot cutting_board)
    (At knife knife_holder)
    (CanNotReach a_bot knife knife_holder)
    (HandEmpty a_bot)
    (isNotFree cutting_board)
    (isNotFree knife_holder)
    (isNotFree tray)
    (isWorkspace cutting_board)
    (ToolHolder knife_holder)
  )
  (:goal (and
    (At apple cutting_board)
  ))
)
