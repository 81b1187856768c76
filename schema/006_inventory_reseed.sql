-- zhest schema, version 6: the inventory is seed data (schema/seed/inventory.json)
-- that grows with the notation (circles in three planes, movement directions out
-- of the frontal plane); a database made before keeps the old one, which the
-- daemon's inventory check refuses. Emptied here, it is put again from the file
-- at the next start (store/seed.c seeds a missing inventory).
DELETE FROM inventory;
