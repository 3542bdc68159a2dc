# The map has a mistake: see maps/bad-region-name.map.yaml.
map: maps/bad-region-name.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
