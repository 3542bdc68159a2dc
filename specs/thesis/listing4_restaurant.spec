# Thesis Listing 4: Listing 3 written in the original grammar with explicit memory propositions.
# Line 10 of the thesis reads "If you are activating memo_dock then visit all dining_rooms"; the
# text (Section 5.4) makes clear memo_customer is meant, so this spec uses memo_customer.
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
