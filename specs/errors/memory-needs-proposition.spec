# A memory sentence whose requirement is "stay there": there is nothing to remember.
map: ../maps/restaurant.map.yaml
sensors: [order]
---
While you are sensing order then stay there
