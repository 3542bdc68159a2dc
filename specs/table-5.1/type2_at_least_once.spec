# Table 5.1, Type 2: the requirement has happened (at least once); in the memory dialect a bare
# "go to" means the same.
map: ../maps/restaurant.map.yaml
dialect: memory
---
Robot starts in entrance
Visit check_in_desk at least once
Go to kitchen
Repeatedly visit room1
