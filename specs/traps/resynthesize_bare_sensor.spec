# Formula 4.1 reads the new-region sensor at the step the robot re-synthesizes: the bare form
# "If S then do re-synthesize" is found' -> resynthesize', as "If you are sensing S" is.
map: ../maps/restaurant.map.yaml
sensors: [found]
---
Robot starts in entrance with false
Environment starts with false
Group Rooms is room1
If found then do re-synthesize and add it to Rooms
Visit all Rooms
