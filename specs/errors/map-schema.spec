# The map has a mistake: see maps/map-schema.map.yaml.
map: maps/map-schema.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
