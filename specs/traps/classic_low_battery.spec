# The classic reading of "If you are sensing low_battery then go to loading_dock" is
# []<>(low_battery -> loading_dock): met whenever the battery is fine, so the robot need never go
# while it is low (only if it stays low for ever). `hindsight run` counts such meetings as vacuous,
# `explain` warns; the memory dialect's "After ... then visit ... until ..." says what is meant.
map: ../maps/restaurant.map.yaml
sensors: [low_battery]
dialect: classic
---
Robot starts in entrance
Environment starts with false
Visit room1
Visit kitchen
If you are sensing low_battery then go to loading_dock
