# The map has a mistake: see maps/map-syntax.map.yaml.
map: maps/map-syntax.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
