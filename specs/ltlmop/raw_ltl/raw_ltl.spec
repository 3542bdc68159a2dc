# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Raw LTL (parser: ltl): assumptions, a line of dashes, guarantees; regions bare or with s.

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
raw_ltl.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
order, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
dock = p3
aisle = p2
shelf = p1
others = 

Spec: # Specification in structured English
# the environment: no order at first, and an order is gone once released
!e.order
[](s.release -> !next(e.order))
--
s.dock & !s.grab & !s.release & !s.carrying
[](next(s.grab) <-> (next(e.order) & next(shelf) & !s.carrying))
[](next(s.release) <-> (next(s.dock) & s.carrying))
[](next(s.carrying) <-> ((s.carrying | next(s.grab)) & !next(s.release)))
[]<>(shelf)
[]<>(!s.carrying | dock)
[] <> (aisle)
