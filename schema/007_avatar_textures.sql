-- zhest schema, version 7: an imported avatar keeps its base-colour textures
-- (issue 11). `parts` says which triangles each image is drawn on: a JSON
-- array of [first triangle, triangles, image] covering the mesh in order,
-- image -1 for none; NULL is one untextured run (the built-in avatars). The
-- images are the PNG or JPEG bytes the file carried, numbered from 0.
ALTER TABLE avatars ADD COLUMN parts TEXT;

CREATE TABLE avatar_images (
    avatar_id TEXT NOT NULL REFERENCES avatars(id) ON DELETE CASCADE,
    n         INTEGER NOT NULL CHECK (n >= 0),
    mime      TEXT NOT NULL CHECK (mime IN ('image/png', 'image/jpeg')),
    data      BLOB NOT NULL,
    PRIMARY KEY (avatar_id, n)
);
