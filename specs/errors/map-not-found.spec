# The map's file name is misspelt.
map: ../maps/firefigthing.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
