# The map has a mistake: see maps/too-few-points.map.yaml.
map: maps/too-few-points.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
