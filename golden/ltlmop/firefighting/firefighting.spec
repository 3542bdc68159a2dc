# Imported from the LTLMoP project firefighting.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: firefighting.map.yaml
sensors: [person, hazardous_item]
actions: [pick_up, drop, radio]
customs: [carrying_item]
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
# Initial conditions
Environment starts with false
Robot starts in porch with false
# Assumptions about the environment
If you were in porch then do not hazardous_item
If you were in porch then do not person
# Pick up hazardous items, drop them on the porch
Do pick_up if and only if you are sensing hazardous_item and you are not activating carrying_item
carrying_item is set on pick_up and reset on drop
Do drop if and only if you are in porch and you are activating carrying_item
If you were not activating carrying_item then always not porch
# Radio the people you find, and wait for them
Do radio if and only if you are sensing person
If you are activating radio or you were activating radio then stay there
# Patrol the house
If you are not activating carrying_item and you are not activating radio then visit living
If you are not activating carrying_item and you are not activating radio then visit kitchen
If you are not activating carrying_item and you are not activating radio then visit bedroom
If you are not activating carrying_item and you are not activating radio then visit hallway
If you are not activating carrying_item and you are not activating radio then visit deck
If you are activating carrying_item and you are not activating radio then visit porch
