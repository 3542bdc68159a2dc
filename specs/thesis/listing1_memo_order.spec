# Thesis Listing 1 (Section 3.2): remembering an order with an explicit memory proposition.
map: ../maps/restaurant.map.yaml
sensors: [order]
customs: [memo_order]
dialect: classic
---
Robot starts in entrance with false
Environment starts with false
Do memo_order if and only if you are sensing order or you were activating memo_order
If you are activating memo_order then visit kitchen
