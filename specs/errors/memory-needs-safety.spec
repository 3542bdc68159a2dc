# "Once ... from now on" is for safety requirements; a goal needs "After ... repeatedly".
map: ../maps/restaurant.map.yaml
sensors: [truck]
---
Once you have sensed truck then visit loading_dock from now on
