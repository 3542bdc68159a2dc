# The map has a mistake: see maps/duplicate-region.map.yaml.
map: maps/duplicate-region.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
