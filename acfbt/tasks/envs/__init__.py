"""ManiSkill environments of the ACF tasks."""
