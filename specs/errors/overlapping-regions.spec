# The map has a mistake: see maps/overlapping-regions.map.yaml.
map: maps/overlapping-regions.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit porch
