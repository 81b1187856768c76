-- zhest schema, version 4: provenance in Ukrainian beside the English one,
-- for the sign's page in either language ('' when only English exists).
ALTER TABLE signs ADD COLUMN provenance_uk TEXT NOT NULL DEFAULT '';
