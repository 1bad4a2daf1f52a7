"""Function-word classes the parser's rules look for."""

from __future__ import annotations

from typing import Final

FIRST_PERSON: Final = frozenset({"i", "me", "my", "mine", "myself", "we", "us", "our", "ours", "ourselves"})
SECOND_PERSON: Final = frozenset({"you", "your", "yours", "yourself", "yourselves", "u", "ur", "ya"})
THIRD_PERSON: Final = frozenset({"he", "him", "his", "himself", "she", "her", "hers", "herself", "they", "them",
                                 "their", "theirs", "themselves"})
#: Subjects that are things, not people: their clauses evaluate the thing.
THINGS: Final = frozenset({"it", "that", "this", "there", "these", "those"})
#: Auxiliaries by tense; only present-tense emotions count for chat.
PAST: Final = frozenset({"was", "were", "had", "did", "been", "used"})
FUTURE: Final = frozenset({"will", "shall", "gonna"})
NEGATORS: Final = frozenset({"not", "no", "never", "nothing", "nobody", "none", "neither", "nor", "without",
                             "hardly", "barely", "cannot", "nowhere", "nope", "nah"})
#: Conjunctions split a sentence into clauses; the first group joins like with like.
JOINING: Final = frozenset({"and", "or", "also", "plus", "as", "well"})
CONTRASTING: Final = frozenset({"but", "yet", "although", "though", "however", "whereas", "while", "except"})
CLAUSE_BREAKS: Final = JOINING | CONTRASTING | frozenset({"because", "since", "so", ",", ";", ":", "-", "that"})
CONDITIONALS: Final = frozenset({"if", "when", "whenever", "unless", "provided", "assuming", "suppose", "supposing"})
INTENSIFIERS: Final = frozenset({"very", "so", "really", "extremely", "too", "totally", "absolutely", "incredibly",
                                 "super", "truly", "deeply", "terribly", "awfully", "utterly", "completely",
                                 "highly", "insanely", "seriously", "such", "sooo", "soooo", "veryy", "damn"})
DIMINISHERS: Final = frozenset({"slightly", "somewhat", "bit", "little", "kinda", "sorta", "rather", "fairly",
                                "mildly", "partly", "almost"})

#: Chat spellings and contractions, expanded before the rules run.
CONTRACTIONS: Final = {
           "i'm": ("i", "am"), "im": ("i", "am"), "i've": ("i", "have"), "ive": ("i", "have"),
           "i'll": ("i", "will"), "i'd": ("i", "would"), "can't": ("can", "not"), "cant": ("can", "not"),
           "won't": ("will", "not"), "wont": ("will", "not"), "don't": ("do", "not"), "dont": ("do", "not"),
           "doesn't": ("does", "not"), "doesnt": ("does", "not"), "didn't": ("did", "not"), "didnt": ("did", "not"),
           "isn't": ("is", "not"), "isnt": ("is", "not"), "aren't": ("are", "not"), "arent": ("are", "not"),
           "wasn't": ("was", "not"), "wasnt": ("was", "not"), "weren't": ("were", "not"),
           "haven't": ("have", "not"), "havent": ("have", "not"), "hasn't": ("has", "not"),
           "hadn't": ("had", "not"), "couldn't": ("could", "not"), "couldnt": ("could", "not"),
           "wouldn't": ("would", "not"), "wouldnt": ("would", "not"), "shouldn't": ("should", "not"),
           "ain't": ("is", "not"), "ain": ("is", "not"), "you're": ("you", "are"), "youre": ("you", "are"),
           "we're": ("we", "are"), "they're": ("they", "are"), "he's": ("he", "is"), "she's": ("she", "is"),
           "it's": ("it", "is"), "that's": ("that", "is"), "gonna": ("gonna",), "wanna": ("want", "to"),
       }

#: Abbreviations that do not end a sentence however they are followed.
TITLES: Final = frozenset({"mr", "mrs", "ms", "dr", "prof", "st", "sr", "jr", "mt", "gen", "col", "lt", "sgt", "rev",
                           "hon", "capt", "cmdr", "gov", "pres", "vs", "fig", "no", "nos", "vol", "pp", "approx",
                           "ca", "cf", "dept", "est", "inc", "ltd", "co", "corp", "jan", "feb", "mar", "apr", "jun",
                           "jul", "aug", "sep", "sept", "oct", "nov", "dec"})
#: Abbreviations that end a sentence only before a capitalised word.
ABBREVIATIONS: Final = frozenset({"etc", "e.g", "i.e", "a.m", "p.m", "u.s", "u.k", "e.u", "al", "ph.d", "b.a", "m.a"})

#: Words that make a short question an expression of surprise ("Really?", "What?!").
SURPRISE_CUES: Final = frozenset({"really", "what", "seriously", "oh", "wow", "whoa", "huh", "so", "kidding",
                                  "truly", "indeed", "no", "way", "god", "gosh", "believe"})
