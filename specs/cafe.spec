# A cafe robot: it serves at the counter, meets the first delivery at the back door, and fetches from
# the galley after each request (specs/cafe.scenario.yaml runs it).
map: maps/cafe.map.yaml
sensors: [delivery, request]
actions: []
dialect: memory
---
Robot starts in door with false
Environment starts with false
Go to counter.
After the first time you have sensed delivery, go to back_door.
After each time you have sensed request, go to galley.
