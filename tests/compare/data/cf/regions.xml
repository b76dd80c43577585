<?xml version="1.0"?>
<standardized_region_list>
<version_number>0</version_number>
<date>2026-01-01T00:00:00Z</date>
<entry id="global"></entry>
</standardized_region_list>
