# Thesis Listing 3 (Example 3, Section 5.3): the restaurant waiter with implicit memory.
map: ../maps/restaurant.map.yaml
sensors: [truck, customer, order]
actions: [wear_tux]
dialect: memory
---
Robot starts in entrance with false
Environment starts with false
Go to check_in_desk.
After the first time you have sensed truck, go to loading_dock.
Only once you have visited loading_dock then do wear_tux from now on.
Group dining_rooms is room1, room2, room3
After you have sensed customer then visit all dining_rooms until you are sensing order.
After each time you have sensed order, go to kitchen.
