<?xml version="1.0"?>
<standard_name_table>
<version_number>0</version_number>
<last_modified>2026-01-01T00:00:00Z</last_modified>
<entry id="time"><canonical_units>s</canonical_units></entry>
</standard_name_table>
