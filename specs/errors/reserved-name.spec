# 'stay' is a word of the language, so it cannot name an action.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio, stay]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
