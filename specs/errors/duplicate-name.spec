# 'kitchen' is a region of the map, so it cannot also be an action.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio, kitchen]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit deck
