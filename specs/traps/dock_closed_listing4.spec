# Listing 4 of the thesis and three sentences more, to show where Listings 3 and 4 differ
# (docs/memory.md, "Listing 3 against Listing 4"): the truck pulls in only while the robot is at the
# loading dock (it opens the gate), and then takes the dock, which the robot may not enter while the
# truck is there; the robot must open the gate at least once.
# Listing 4's line 5 is met by the visit before the truck (memo_dock), so this is realizable.
map: ../maps/restaurant.map.yaml
sensors: [truck, customer, order]
actions: [wear_tux]
customs: [memo_check_in, memo_truck, memo_dock, memo_customer, memo_order]
dialect: classic
---
Robot starts in entrance with false
Environment starts with false
Do memo_check_in if and only if you are in check_in_desk or you were activating memo_check_in
Repeatedly visit memo_check_in
Do memo_truck if and only if you are sensing truck or you were activating memo_truck
Do memo_dock if and only if you are in loading_dock or you were activating memo_dock
If you are activating memo_truck then visit memo_dock
If you are activating memo_dock then do wear_tux
If you are not activating memo_dock then do not wear_tux
Do memo_customer if and only if (you are sensing customer or you were activating memo_customer) and you are not sensing order
Group dining_rooms is room1, room2, room3
If you are activating memo_customer then visit all dining_rooms
Do memo_order if and only if (you are sensing order or you were activating memo_order) and you are not in kitchen
If you are activating memo_order then visit kitchen
Repeatedly visit memo_dock
If you were not in loading_dock and you did not sense truck then do not sense truck
If you are sensing truck then always not loading_dock
