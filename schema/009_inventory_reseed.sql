-- zhest schema, version 9: the inventory gains the zigzag path and finger play
-- (a wrist movement), and the arcs' and waves' descriptions say that a
-- movement's travel sends them other ways; as in version 6, a stored inventory
-- is emptied here and put again from schema/seed/inventory.json at the next start.
DELETE FROM inventory;
