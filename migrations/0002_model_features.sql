-- Models carry their feature map (features -> PCA weights, issue 6) and their size.
ALTER TABLE models ADD COLUMN features TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(features));
ALTER TABLE models ADD COLUMN component_count INTEGER NOT NULL DEFAULT 0 CHECK (component_count >= 0);
ALTER TABLE models ADD COLUMN member_count INTEGER NOT NULL DEFAULT 0 CHECK (member_count >= 0);
