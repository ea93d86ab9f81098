# Exp 2A (graphs/exp2a.yaml) with hmi.operator_model in place of the scripted timeline: the operator reacts to what
# they see and says in operator terms what the paper's operator did (docs/operator-model.md, "Exp 2A").
#   trellis run graphs/examples/exp2a_operator_model.yaml -o out/exp2a_operator
base: ../exp2a.yaml
name: exp2a_operator_model
description: Exp 2A with a reactive operator model forcing Obs2 and Obs3 to the right.
blocks:
  operator:
    type: hmi.operator_model
    params:
      reaction_delay: 0.25
      intents:
        # Within 3 m of Obs2 (inside the near headland turn), take the gap between it and the row end: turn right
        # round the end of the middle tree line (0, 4.05) at 0.56 m, slowly, until heading along the next aisle.
        - {do: shortcut, when: near, obstacle: Obs2, within: 3.0, x: 0, y: 4.05, side: right, margin: 0.56,
           speed: 0.25, heading: 0}
        # Then bring the robot onto the next aisle's centre (y = 5.4, heading +X) and let go.
        - {do: follow, x: 0, y: 5.4, heading: 0, speed: 0.5, duration: 3}
        # Within 2 m of Obs3 (closer than the 2.3 m across the tree line from the aisle before), pass it on its right with 0.3 m beyond its safe circle, then let go.
        - {do: pass, when: near, obstacle: Obs3, within: 2.0, side: right, margin: 0.3, speed: 0.6}
wires:
  - robot.pose -> operator.pose
  - obstacles.obstacles -> operator.obstacles
  - stick.stick -> operator.stick
log:
  signals: [operator.intent]
