# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# ltlmop-empty-region (a warning): a region drawn with two points is left out.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)

CompileOptions:
convexify: True
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: False
decompose: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
empty-region.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in aisle
Visit shelf
