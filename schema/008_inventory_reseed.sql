-- zhest schema, version 8: the inventory gains the arcs that bulge sideways
-- (semicircle_left, semicircle_right); as in version 6, a stored inventory is
-- emptied here and put again from schema/seed/inventory.json at the next start.
DELETE FROM inventory;
