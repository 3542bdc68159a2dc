# The firefighting mission made unrealizable: the environment can alternate fire (the deck is
# closed) and people (the robot must stop), so the robot never reaches the deck.
map: maps/firefighting.map.yaml
sensors: [person, fire, hazardous_item]
actions: [pick_up, drop, radio, extinguish]
customs: [carrying_item, alarm]
dialect: classic
initial: robotics
encoding: binary
---
# Initial conditions
Environment starts with false
Robot starts in porch with false

# Environment assumptions
If you were in porch then do not person
Always not (fire and hazardous_item)
Infinitely often sense not fire
Infinitely often sense not person
If you are sensing fire then sense not hazardous_item

# Safety
Always not deck unless you are not sensing fire
Do radio if and only if you are sensing person
If you are sensing fire then do not living
If start of fire then do extinguish
If end of fire then do not extinguish
If you were activating extinguish and you are not sensing fire then do not extinguish
If you are sensing hazardous_item and you are not activating carrying_item then do pick_up
If you did not activate pick_up then do not drop
carrying_item is set on pick_up and reset on drop
alarm is toggled on start of fire or end of fire
If you are sensing person then stay there

# Goals
Visit deck
Go to kitchen
Infinitely often do not radio
If you are not activating carrying_item then visit bedroom
If you are activating carrying_item then go to porch and stay there
If you sensed person then go to hallway
Infinitely often (you were in living or you were in kitchen)
