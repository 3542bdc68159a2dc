# The map has a mistake: see maps/self-intersecting-region.map.yaml.
map: maps/self-intersecting-region.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
