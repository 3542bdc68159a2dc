# Imported from the LTLMoP project walls.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: walls.map.yaml
sensors: [smoke]
actions: []
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in west
If you are sensing smoke then visit east
Visit west
Infinitely often not smoke
