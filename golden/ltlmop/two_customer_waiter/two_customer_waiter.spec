# Imported from the LTLMoP project two_customer_waiter.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: two_customer_waiter.map.yaml
sensors: [order_rice, order_sake, rice_ready, sake_ready, c1_order, c2_order]
actions: [pickup, deliver]
customs: [FoodObtained, Orderc1c2, SakeOrdered, RiceOrdered]
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in bar
# The customers never order at once
If you sensed c1_order then do not c2_order
If you sensed c2_order then do not c1_order
# The kitchen and the bar serve what was ordered
If you are activating RiceOrdered and you are not activating FoodObtained then infinitely often sense rice_ready
If you are activating SakeOrdered and you are not activating FoodObtained then infinitely often sense sake_ready
# Remember the orders, and who ordered
RiceOrdered is set on order_rice and reset on deliver
SakeOrdered is set on order_sake and reset on deliver
If start of RiceOrdered then stay there
If start of SakeOrdered then stay there
Orderc1c2 is set on c1_order and reset on c2_order
If start of c1_order then stay there
# Pick up where the food is ready, deliver at the table that ordered
Do pickup if and only if you are in kitchen and you are sensing rice_ready and you are activating RiceOrdered or you are in bar and you are sensing sake_ready and you are activating SakeOrdered
FoodObtained is set on pickup and reset on deliver
If you are activating SakeOrdered or RiceOrdered and you are activating FoodObtained and you are activating Orderc1c2 and you are in table1 then do deliver
If you are activating SakeOrdered or RiceOrdered and you are activating FoodObtained and you are not activating Orderc1c2 and you are in table2 then do deliver
Do not deliver unless you are in table1 and you are activating FoodObtained and you are activating Orderc1c2 or you are in table2 and you are activating FoodObtained and you are not activating Orderc1c2
Do not deliver unless you were activating SakeOrdered or RiceOrdered
If you are activating pickup then do not deliver
# Goals
If you are activating RiceOrdered and you are sensing rice_ready and you are not activating FoodObtained then visit kitchen
If you are activating SakeOrdered and you are sensing sake_ready and you are not activating FoodObtained then visit bar
If you are activating SakeOrdered or RiceOrdered and you are activating FoodObtained and you are activating Orderc1c2 then visit table1 and deliver
If you are activating SakeOrdered or RiceOrdered and you are activating FoodObtained and you are not activating Orderc1c2 then visit table2 and deliver
