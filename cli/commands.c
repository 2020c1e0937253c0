/*
 * The command table: every command olhar has, in the order `olhar help`
 * lists them. Each entry is defined in its own cli/cmd_*.c file.
 */
#include "cli/cli.h"

extern const struct cmd_entry cmd_help_entry;
extern const struct cmd_entry cmd_version_entry;
extern const struct cmd_entry cmd_db_init_entry;
extern const struct cmd_entry cmd_db_check_entry;
extern const struct cmd_entry cmd_db_backup_entry;
extern const struct cmd_entry cmd_db_stats_entry;
extern const struct cmd_entry cmd_db_diff_entry;
extern const struct cmd_entry cmd_db_merge_entry;
extern const struct cmd_entry cmd_film_add_entry;
extern const struct cmd_entry cmd_film_list_entry;
extern const struct cmd_entry cmd_film_edit_entry;
extern const struct cmd_entry cmd_film_rm_entry;
extern const struct cmd_entry cmd_film_history_entry;
extern const struct cmd_entry cmd_film_alias_entry;
extern const struct cmd_entry cmd_film_aliases_entry;
extern const struct cmd_entry cmd_film_merge_entry;
extern const struct cmd_entry cmd_character_list_entry;
extern const struct cmd_entry cmd_character_rename_entry;
extern const struct cmd_entry cmd_character_merge_entry;
extern const struct cmd_entry cmd_annotator_list_entry;
extern const struct cmd_entry cmd_annotator_rename_entry;
extern const struct cmd_entry cmd_emotion_list_entry;
extern const struct cmd_entry cmd_emotion_add_entry;
extern const struct cmd_entry cmd_emotion_alias_entry;
extern const struct cmd_entry cmd_annotate_add_entry;
extern const struct cmd_entry cmd_annotate_edit_entry;
extern const struct cmd_entry cmd_annotate_rm_entry;
extern const struct cmd_entry cmd_annotate_restore_entry;
extern const struct cmd_entry cmd_annotate_history_entry;
extern const struct cmd_entry cmd_annotate_show_entry;
extern const struct cmd_entry cmd_annotate_list_entry;
extern const struct cmd_entry cmd_annotate_import_entry;
extern const struct cmd_entry cmd_annotate_export_entry;
extern const struct cmd_entry cmd_annotate_form_entry;
extern const struct cmd_entry cmd_annotate_suggest_entry;
extern const struct cmd_entry cmd_gdl_check_entry;
extern const struct cmd_entry cmd_gdl_fmt_entry;
extern const struct cmd_entry cmd_gdl_show_entry;
extern const struct cmd_entry cmd_gdl_import_entry;
extern const struct cmd_entry cmd_gdl_export_entry;
extern const struct cmd_entry cmd_compile_entry;
extern const struct cmd_entry cmd_coverage_entry;
extern const struct cmd_entry cmd_agreement_entry;
extern const struct cmd_entry cmd_check_entry;
extern const struct cmd_entry cmd_generate_entry;
extern const struct cmd_entry cmd_model_check_entry;
extern const struct cmd_entry cmd_plot_entry;
extern const struct cmd_entry cmd_preview_entry;
extern const struct cmd_entry cmd_render_entry;
extern const struct cmd_entry cmd_study_make_entry;
extern const struct cmd_entry cmd_study_import_entry;
extern const struct cmd_entry cmd_study_report_entry;
extern const struct cmd_entry cmd_study_export_entry;

const struct cmd_entry *const cli_commands[] = {
	&cmd_help_entry,
	&cmd_version_entry,
	&cmd_db_init_entry,
	&cmd_db_check_entry,
	&cmd_db_backup_entry,
	&cmd_db_stats_entry,
	&cmd_db_diff_entry,
	&cmd_db_merge_entry,
	&cmd_film_add_entry,
	&cmd_film_list_entry,
	&cmd_film_edit_entry,
	&cmd_film_rm_entry,
	&cmd_film_history_entry,
	&cmd_film_alias_entry,
	&cmd_film_aliases_entry,
	&cmd_film_merge_entry,
	&cmd_character_list_entry,
	&cmd_character_rename_entry,
	&cmd_character_merge_entry,
	&cmd_annotator_list_entry,
	&cmd_annotator_rename_entry,
	&cmd_emotion_list_entry,
	&cmd_emotion_add_entry,
	&cmd_emotion_alias_entry,
	&cmd_annotate_add_entry,
	&cmd_annotate_edit_entry,
	&cmd_annotate_rm_entry,
	&cmd_annotate_restore_entry,
	&cmd_annotate_history_entry,
	&cmd_annotate_show_entry,
	&cmd_annotate_list_entry,
	&cmd_annotate_import_entry,
	&cmd_annotate_export_entry,
	&cmd_annotate_form_entry,
	&cmd_annotate_suggest_entry,
	&cmd_gdl_check_entry,
	&cmd_gdl_fmt_entry,
	&cmd_gdl_show_entry,
	&cmd_gdl_import_entry,
	&cmd_gdl_export_entry,
	&cmd_compile_entry,
	&cmd_coverage_entry,
	&cmd_agreement_entry,
	&cmd_check_entry,
	&cmd_generate_entry,
	&cmd_model_check_entry,
	&cmd_plot_entry,
	&cmd_preview_entry,
	&cmd_render_entry,
	&cmd_study_make_entry,
	&cmd_study_import_entry,
	&cmd_study_report_entry,
	&cmd_study_export_entry,
	NULL,
};
