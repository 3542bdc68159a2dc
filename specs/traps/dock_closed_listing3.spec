# Listing 3 of the thesis and three sentences more, to show where Listings 3 and 4 differ
# (docs/memory.md, "Listing 3 against Listing 4"): the truck pulls in only while the robot is at the
# loading dock (it opens the gate), and then takes the dock, which the robot may not enter while the
# truck is there; the robot must open the gate at least once.
# Listing 3's line 2 (*5) wants a dock visit after the truck, which the environment can prevent
# for ever: unrealizable.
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
Go to loading_dock
If you were not in loading_dock and you did not sense truck then do not sense truck
If you are sensing truck then always not loading_dock
