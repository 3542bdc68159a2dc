# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Raw LTL whose formulas conflict: the shelf is forbidden and a goal; LTLMoP names such specs unreal.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
grab, 1
release, 1
beep, 0

CompileOptions:
convexify: True
parser: ltl
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: False
decompose: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions
carrying

RegionFile: # Relative path of region description file
raw_ltl_unreal.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
order, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
dock = p3
aisle = p2
shelf = p1
others = 

Spec: # Specification in structured English
!e.order
--
s.dock
[](!next(s.shelf))
[]<>(s.shelf)
