# "After ... repeatedly" is for goals; a safety needs "Once ... from now on".
map: ../maps/restaurant.map.yaml
sensors: [truck]
actions: [wear_tux]
---
After you have sensed truck then do wear_tux repeatedly
