# Perfect tense says that something has happened; an initial condition (nothing has happened yet),
# a memory sentence's requirement and a 'while' condition (read as it is now) give it no meaning.
map: ../maps/restaurant.map.yaml
sensors: [truck, customer]
actions: [wear_tux]
---
Environment starts with you have sensed truck
While you have sensed customer then visit room2
Once you are sensing truck then always you have activated wear_tux from now on
