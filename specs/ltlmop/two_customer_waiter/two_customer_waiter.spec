# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# LTLMoP's two-customer waiter, whose slugsin LTLMoP produced is ../shared/bench/slugs/two_customer_waiter.slugsin:
# 15 regions given by Transitions only (the slugsin's topology), 6 sensors, 2 actions, 4 customs.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
pickup, 1
deliver, 1

CompileOptions:
convexify: False
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: slugs
fastslow: False
decompose: False

CurrentConfigName:
basicsim

Customs: # List of custom propositions
FoodObtained
Orderc1c2
SakeOrdered
RiceOrdered

RegionFile: # Relative path of region description file
two_customer_waiter.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
order_rice, 1
order_sake, 1
rice_ready, 1
sake_ready, 1
c1_order, 1
c2_order, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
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
