# The map has a mistake: see maps/empty-map.map.yaml.
map: maps/empty-map.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
