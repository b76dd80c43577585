<?xml version="1.0"?>
<area_type_table>
<version_number>0</version_number>
<date>2026-01-01T00:00:00Z</date>
<entry id="all_area_types"></entry>
</area_type_table>
