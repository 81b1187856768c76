-- zhest schema, version 10: the inventory gains the finger states double_bent
-- and double_hooked (HamNoSys hamdoublebent, hamdoublehooked); as in version 6,
-- a stored inventory is emptied here and put again from
-- schema/seed/inventory.json at the next start.
DELETE FROM inventory;
