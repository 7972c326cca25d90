; Slice Food: slice the carrot that lies on the tray (on the cutting board, with both arms).
(define (problem slice_food)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    knife - tool
    carrot - food
    tray cutting_board knife_holder - location
  )
  (:init
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (At carrot tray)
    (isNotFree tray)
    (At knife knife_holder)
    (isNotFree knife_holder)
    (ToolHolder knife_holder)
    (isWorkspace cutting_board)
    (CanNotReach a_bot knife knife_holder)
  )
  (:goal (and
    (isSliced carrot)
  ))
)
