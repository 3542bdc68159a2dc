# Three mistakes in three sentences: all three are reported in one run.
map: ../maps/firefighting.map.yaml
sensors: [fire, person]
actions: [radio, extinguish]
---
Robot starts in porch
If you are sensing fire do extinguish
Always not (living and kitchen
Do radio if and only if you are sensing person
Patrol kitchen
